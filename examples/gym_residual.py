"""A Gymnasium environment of the paper's scenario: a random residual on the commanded output
accelerations v (eq. 13) for 1000 steps (10 s: 10 physics steps of 1 ms each), and the return.
Needs the `gym` extra (pip install -e '.[gym]').

    python examples/gym_residual.py
"""

import gymnasium as gym
import numpy as np

import contourwalk.envs  # noqa: F401 - registers contourwalk/Paper-v0 and contourwalk/Ground-v0

env = gym.make("contourwalk/Paper-v0", frame_skip=10)  # the action: 11 values in [-1, 1], times 5 m/s² (rad/s²)
obs, info = env.reset(seed=0)
rng = np.random.default_rng(0)
ret, episodes = 0.0, 1
for step in range(1000):
    action = rng.uniform(-1.0, 1.0, env.action_space.shape).astype(np.float32)
    obs, reward, terminated, truncated, info = env.step(action)
    ret += reward
    if terminated or truncated:
        print(f"episode ended at t = {info['time']:.2f} s: {info['stop_reason']}")
        obs, info = env.reset()
        episodes += 1
print(f"1000 steps, {info['time']:.2f} s simulated, {info['steps']} touchdowns, "
      f"|y_h| {abs(obs[1]) * 1e3:.3f} mm, |x_h - s_d| {abs(obs[0]) * 1e3:.3f} mm: return {ret:.2f}")
env.close()
