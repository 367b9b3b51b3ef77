# Merged over tiny.yaml (which gives engine.seeds) by ctest workflow_seed_and_seeds: both
# forms at once are refused.
engine:
  seed: 3
