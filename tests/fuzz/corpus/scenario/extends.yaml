extends: frontal_approach.yaml
name: fuzz_extends
robot: {max_speed: 0.8}
