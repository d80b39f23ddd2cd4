# The paper's recipe at the embedded model's sizes, as the default was trained before issue 13:
# SigLIP caption pre-training, frozen LM, SFT(projector), reference-free DPO, image-only prompt.
# Kept as the "paper recipe" row of model/weights/esocialnav-tiny/MODEL.md. Its data is the
# default's export without --observation (docs/training.md). Deviations from the paper are
# marked DEVIATION.
format: socnav/train@1
data: out/data/esocialnav-tiny-paper
out: out/train/esocialnav-tiny-paper
seed: 0
threads: 2
checkpoint_every: 100
save_dtype: f16
model:
  image_size: 96           # frames are rendered at 384 px and resized bicubically, as SigLIP's processor does
  patch_size: 16           # 6 x 6 = 36 image tokens
  vision: {hidden: 96, layers: 4, heads: 4, intermediate: 384}
  lm: {hidden: 128, layers: 2, heads: 4, intermediate: 512}
  max_positions: 512
  projector: mlp2x_gelu
  vision_feature_layer: -2
tokenizer: {vocab_size: 768, min_frequency: 2}
foundation:
  vision: {epochs: 20, lr: 1.0e-3, warmup: 0.05, weight_decay: 0.01, batch: 32}
  lm: {epochs: 2, lr: 2.0e-3, warmup: 0.05, weight_decay: 0.01, batch: 16}
  embed_dim: 96
  text_hidden: 96
  text_layers: 1
  text_heads: 4
sft:
  variant: projector
  epochs: 10               # DEVIATION: paper 20 (compute: the whole recipe must train in < 90 min on 2 cores)
  lr: 1.0e-3               # DEVIATION: paper 5e-5 (far too low for a freshly initialised projector in 10 epochs)
  warmup: 0.03             # paper
  batch: 16
  single_turn: action      # DEVIATION: also the action question alone (what the policy asks)
  lora: {r: 64, alpha: 16, dropout: 0.05}
dpo:
  init: sft-projector
  loss: paper              # reference-free, summed log-probs, as the paper writes it
  beta: 0.1                # paper
  epochs: 2                # DEVIATION: paper 5
  lr: 1.0e-4               # DEVIATION: paper 5e-5
  warmup: 0.03
  batch: 8
  lora: {r: 64, alpha: 16, dropout: 0.05}
