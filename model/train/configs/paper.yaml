# The paper's training recipe (E-SocialNav, Xiao et al.; /work/shared/reference/esocialnav.md)
# on the embedded model's sizes: stage I trains only the projector for 20 epochs at lr 5e-5 with
# 3% warm-up, loss on assistant tokens; stage II trains only LoRA (r 64, alpha 16, dropout 0.05,
# every linear layer of the LM) for 5 epochs with beta 0.1 and the paper's reference-free loss.
# Every key not written here takes its default, which is the paper's value where it has one.
# Stage 0 (foundations) stands in for the pretrained SigLIP and Phi-2 that cannot be downloaded.
format: socnav/train@1
data: out/data/esocialnav-tiny
out: out/train/paper
seed: 0
threads: 2
model:
  image_size: 96
  patch_size: 16
  vision: {hidden: 96, layers: 4, heads: 4, intermediate: 384}
  lm: {hidden: 128, layers: 2, heads: 4, intermediate: 512}
  max_positions: 512
tokenizer: {vocab_size: 768}
sft:
  variant: projector
  epochs: 20
  lr: 5.0e-5
  warmup: 0.03
  batch: 8
dpo:
  init: sft-projector
  loss: paper
  beta: 0.1
  epochs: 5
  lr: 5.0e-5
  warmup: 0.03
  batch: 8
