# Original DGR: independent generated states labelled by the previous policy.
name: dgr
sample_factor: 10       # images per earlier task = factor x the new task's demonstrations (the paper's 10x)
