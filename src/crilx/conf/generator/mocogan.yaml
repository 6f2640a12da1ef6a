# MoCoGAN-style video generator (content code + GRU motion codes, image and video critics), for tdgr.
name: mocogan
steps: ${budget.video_steps}
batch_size: ${budget.video_batch}
