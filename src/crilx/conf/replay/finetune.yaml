# No replay: task t is learned from its own demonstrations only (the lower bound).
name: finetune
