# contourwalk gait family over curvature (docs/contours.md): members made by `contourwalk gait optimize --curvature`
name: curve
members: [curve_k-0.50.yaml, curve_k-0.25.yaml, curve_k+0.00.yaml, curve_k+0.25.yaml, curve_k+0.50.yaml]
