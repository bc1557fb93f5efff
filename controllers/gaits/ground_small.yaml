# contourwalk gait family (docs/ground.md): members made by `contourwalk gait optimize`
name: ground_small
members: [ground_small_0.07.yaml, ground_small_0.13.yaml, ground_small_0.20.yaml, ground_small_0.30.yaml, ground_small_0.40.yaml, ground_small_0.50.yaml, ground_small_0.60.yaml]
