# A seconds-long smoke training (CI and tests): tiny sizes, a few steps per stage.
format: socnav/train@1
data: out/data/smoke
out: out/train/smoke
seed: 0
threads: 1
checkpoint_every: 2
model:
  image_size: 32
  patch_size: 8
  vision: {hidden: 32, layers: 2, heads: 2, intermediate: 64}
  lm: {hidden: 32, layers: 2, heads: 2, intermediate: 64}
  max_positions: 1024
tokenizer: {vocab_size: 400}
foundation:
  vision: {epochs: 1, lr: 1.0e-3, batch: 4, max_steps: 3}
  lm: {epochs: 1, lr: 1.0e-3, batch: 2, max_steps: 3}
  embed_dim: 16
  text_hidden: 32
  text_layers: 1
  text_heads: 2
sft: {variant: projector, epochs: 1, lr: 1.0e-3, batch: 2, max_steps: 3, single_turn: action}
dpo: {init: sft-projector, loss: paper, epochs: 1, lr: 1.0e-3, batch: 2, max_steps: 3, lora: {r: 4, alpha: 8}}
