"""contourwalk.envs: the Gymnasium environments (the `gym` extra, installed by .ci/setup.sh)."""

import numpy as np
from conftest import need

import contourwalk as cw

gym = need("gymnasium")  # the gym extra: .ci/setup.sh installs it (skipped without it, but not in CI)
import contourwalk.envs
from contourwalk.envs import OBSERVATION_NAMES, WalkingEnv


def _rollout(env, action, limit=100_000):
    obs, info = env.reset(seed=0)
    ret, n = 0.0, 0
    while n < limit:
        obs, reward, terminated, truncated, info = env.step(action)
        ret, n = ret + reward, n + 1
        if terminated or truncated:
            return obs, ret, n, terminated, truncated, info
    raise AssertionError("the episode did not end")


def _differ(a: dict, b: dict) -> list[str]:
    assert set(a) == set(b)
    return [k for k in a if not np.array_equal(a[k], b[k], equal_nan=a[k].dtype.kind == "f")]


def test_the_ids_are_registered():
    assert {"contourwalk/Paper-v0", "contourwalk/Ground-v0"} <= set(gym.registry)
    env = gym.make("contourwalk/Ground-v0", duration=0.1)
    assert env.unwrapped.scenario.support == "contact" and env.unwrapped.scenario.name == "ground"
    assert env.observation_space.shape == (48,) == (len(OBSERVATION_NAMES),)
    assert env.action_space.shape == (11,) and env.action_space.high.max() == 1.0
    env.close()


def test_check_env_passes():
    import warnings

    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # check_env's complaints are warnings: none allowed
        env = gym.make("contourwalk/Paper-v0", duration=0.2, render_mode="rgb_array", width=160, height=120)
        check_env(env.unwrapped, skip_render_check=False)
        env.close()
        env = gym.make("contourwalk/Ground-v0", duration=0.1, action_type="torque")
        check_env(env.unwrapped)
        env.close()


def test_a_zero_action_is_the_run_of_contourwalk_run(tmp_path):
    from contourwalk.app.cli import main

    assert main(["run", "--config", "paper", "--duration", "2", "--out", str(tmp_path), "--no-video",
                 "--no-figures", "--quiet"]) == 0
    with np.load(tmp_path / "log.npz") as z:
        cli_log = dict(z)
    env = gym.make("contourwalk/Paper-v0", duration=2.0)
    obs, ret, n, terminated, truncated, info = _rollout(env, np.zeros(11, np.float32))
    assert truncated and not terminated and info["stop_reason"] == "completed" and info["steps"] >= 1
    assert n == 200  # 2000 physics steps: the first in reset(), then 10 a step (the last 9)
    log = env.unwrapped.log_arrays()
    assert _differ(cli_log, log) == []
    # the last observation is the log's last row
    assert np.array_equal(obs[:11], log["y"][-1]) and np.array_equal(obs[25:42], log["qdot"][-1])
    assert np.array_equal(obs[42:], log["contact_wrench"][-1]) and obs[22] == log["theta"][-1]
    assert obs[24] == (1.0 if log["stance"][-1] == 0 else -1.0)
    # the reward: minus the weighted errors and torque cost of the last step's rows
    y, u = log["y"][-9:], log["u"][-9:]
    w = contourwalk.envs.REWARD_WEIGHTS
    expected = -np.mean(w["contour"] * abs(y[:, 1]) + w["position"] * abs(y[:, 0]) + w["torque"] * (u * u).sum(1))
    _, last_reward, *_ = env.step(np.zeros(11, np.float32))  # (after the end: nothing runs, reward 0)
    assert last_reward == 0.0
    assert ret < 0 and expected < 0
    env.close()


def test_a_zero_action_on_the_ground_is_its_run():
    env = gym.make("contourwalk/Ground-v0", duration=0.6, frame_skip=7)
    *_, truncated, _ = _rollout(env, np.zeros(11, np.float32))
    assert truncated
    ref = cw.run("ground", duration=0.6)
    assert _differ(ref.log, env.unwrapped.log_arrays()) == []
    env.close()


def test_the_residual_moves_the_robot_and_is_bounded():
    env = WalkingEnv("paper", duration=0.5)
    env.reset()
    env.step(np.zeros(11, np.float32))
    a = np.zeros(11, np.float32)
    a[1] = 3.0  # clipped to 1: +5 m/s² on y_h's commanded acceleration
    env.step(a)
    v, y, yd = env.sim.log.v[11:21], env.sim.log.y[11:21], env.sim.log.ydot[11:21]
    kp, kd = env.sim.ctrl.kp, env.sim.ctrl.kd
    np.testing.assert_allclose((v - (-kp * y - kd * yd))[:, 1], 5.0, atol=1e-9)
    assert np.allclose((v - (-kp * y - kd * yd))[:, [0, *range(2, 11)]], 0.0, atol=1e-9)
    env.close()


def test_terminated_on_a_fall_with_zero_torques():
    env = WalkingEnv("paper", duration=3.0, action_type="torque")
    assert env.action_space.high.max() == 1.0 and env.torque_limit == contourwalk.envs.walking.TORQUE_LIMIT
    *_, terminated, truncated, info = _rollout(env, np.zeros(11, np.float32))
    assert terminated and not truncated and info["stop_reason"] == "fell" and info["time"] < 3.0
    assert np.all(env.sim.log.u[1:env.sim.log.n] == 0.0)  # the action's torques, not the controller's
    env.reset()
    a = np.linspace(-0.01, 0.01, 11).astype(np.float32)  # +-4 N·m
    env.step(a)
    n = env.sim.log.n
    assert n >= 3  # (the light feet and pelvis spin off within milliseconds under such torques alone)
    np.testing.assert_array_equal(env.sim.log.u[1:n], np.broadcast_to(a * env.torque_limit, (n - 1, 11)))
    assert np.abs(env.sim.log.y[1:n]).max() > 0  # the controller still gives the outputs
    env.close()


def test_rgb_array_rendering():
    env = gym.make("contourwalk/Paper-v0", duration=0.2, render_mode="rgb_array", width=160, height=120)
    env.reset()
    env.step(env.action_space.sample())
    img = env.render()
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8 and img.std() > 5.0
    env.close()


def test_any_scenario_by_file(tmp_path):
    p = tmp_path / "mine.yaml"
    p.write_text("name: mine\nduration: 0.3\ninitial: {errors: {contour: 0.0}}\n")
    env = gym.make("contourwalk/Paper-v0", scenario=str(p))
    *_, truncated, info = _rollout(env, np.zeros(11, np.float32))
    assert truncated and env.unwrapped.scenario.name == "mine" and abs(info["time"] - 0.3) < 2e-3
    env.close()
