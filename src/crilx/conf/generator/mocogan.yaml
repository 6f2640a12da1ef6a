# MoCoGAN-style video generator (content code + GRU motion codes, image and video critics), for tdgr.
name: mocogan
steps: ${budget.video_steps}
batch_size: ${budget.video_batch}
gen_base: ${budget.video_width}
critic_base: ${budget.video_width}
clip_len: ${budget.video_clip}
