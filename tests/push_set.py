"""The push sweep's `set:` that the push-recovery tests run on (scenarios/sweep_ground_push.yaml), as load_scenario
overrides: the disturbance observer, the catch-up rates, the touchdown ramp, the recovery step, the soles' floor,
the ankles' slew limit and the step for the hip's speed, with the lateral capture step (the sweep's second half).
``controller.edge``, in the sweep's set: since 24 December, is not in it: each test adds its own key to this."""

SET_WITH_CAPTURE_STEP = {
    "controller__disturbance_observer": True,
    "controller__catch_up": {"position": 0.1, "contour": 0.1, "ahead": 0.05},
    "controller__touchdown_ramp": True, "controller__recovery": True, "controller__feet_apart": True,
    "controller__ankle_slew": True, "controller__speed_gait": True, "controller__stepping": {"lateral": True},
}
