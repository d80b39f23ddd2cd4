# esocialnav-tiny-route-around-people-people.yaml from nothing: its own tokenizer and foundations
# (trained on these sentences) instead of the route-round-people chain's, then round 0 and three
# canonical DAgger rounds, as the default's chain runs. A second draw of that recipe, and the one
# a default rebuild would run; measured in model/weights/esocialnav-tiny/MODEL.md.
# Data: socnav dataset model/train/configs/data_suite.yaml --out out/data/esocialnav-tiny-rapp-own
#   --samples 2000 --split 0.8 --seed 0 --stride 2 --skip 1 --max-per-episode 6
#   --max-described 3 --max-action-share 0.35 --observation route_around_people,speed,people
format: socnav/train@1
data: out/data/esocialnav-tiny-rapp-own
out: out/train/esocialnav-tiny-rapp-own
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
  vision_feature_layer: -1  # DEVIATION: paper -2; the facts objective trains the layer the VLM reads
  observation: [route_around_people, speed, people]  # DEVIATION: the route round the standing people in view, the speed and the visible people's motion, in words
tokenizer: {vocab_size: 768, min_frequency: 2}
foundation:
  objective: facts         # DEVIATION: supervised facts + teacher action instead of SigLIP captions
  mirror: true             # every other epoch left-right flipped, targets mirrored
  vision: {epochs: 30, lr: 1.0e-3, warmup: 0.05, weight_decay: 0.05, batch: 32}
  lm: {epochs: 2, lr: 2.0e-3, warmup: 0.05, weight_decay: 0.01, batch: 16}
sft:
  variant: full            # DEVIATION: vision + projector + the whole LM (the paper: projector only)
  epochs: 4                # DEVIATION: paper 20 (compute)
  lr: 5.0e-4               # DEVIATION: paper 5e-5
  warmup: 0.03             # paper
  batch: 16
  single_turn: action      # DEVIATION: also the action question alone (what the policy asks)
  action_weight: 10        # DEVIATION: the decision's tokens weigh 10x the other answers'
  lora: {r: 64, alpha: 16, dropout: 0.05}
dpo:
  init: sft-full
  loss: paper              # reference-free, summed log-probs, as the paper writes it
  beta: 0.1                # paper
  epochs: 1                # DEVIATION: paper 5
  lr: 1.0e-4               # DEVIATION: paper 5e-5
  warmup: 0.03
  batch: 8
  lora: {r: 64, alpha: 16, dropout: 0.05}
