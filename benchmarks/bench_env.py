"""Environment speed: single env vs Pendulum-v1, vector env-steps/s, PPO env-time fraction (issue 5).

Usage::

    python benchmarks/bench_env.py [--json OUT.json] [--seed 0] [--seconds 5] [--sizes 64 1024 4096]

Measured in one run on this machine:

* ``single_env_steps_per_s``: ``gym.make("hydrofoil_env/Seakeeping-v0")`` (default kwargs) stepped
  with pre-generated random actions (resets included when an episode ends), and
  ``pendulum_steps_per_s`` for Gymnasium's Pendulum-v1 the same way (target: ours >= 0.25x);
* ``vector``: ``gym.make_vec(..., vectorization_mode="vector_entry_point")`` env-steps/s at each N
  (target >= 100,000 at N = 4096);
* ``ppo_env_time_fraction``: the share of SB3 PPO's ``learn`` wall time spent inside the env
  (``HydrofoilSB3VecEnv`` with 8 envs; reset + step time / total; target <= 10 %).

Also recorded: the single-env and Pendulum rates per CPU second of this process
(``*_cpu_steps_per_s``, ``single_vs_pendulum_cpu``) and the 1-minute load average, since the
machine may be shared.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import gymnasium as gym
import numpy as np

import hydrofoil_env  # noqa: F401

ENV_ID = "hydrofoil_env/Seakeeping-v0"


def steps_per_s(env: gym.Env, seconds: float, seed: int, min_steps: int = 20, cpu: list | None = None) -> float:
    """Steps/s of a Gymnasium env with pre-generated actions (after a warm-up).

    If ``cpu`` is a list, the steps per CPU second of this process are appended to it (the machine
    may be shared: wall-clock rates then understate the env, CPU-time rates much less).
    """
    rng = np.random.default_rng(seed)
    actions = rng.uniform(env.action_space.low, env.action_space.high,
                          (4096, *env.action_space.shape)).astype(env.action_space.dtype)
    env.reset(seed=seed)
    for k in range(10):  # warm-up (numba compile, caches)
        if any(env.step(actions[k])[2:4]):
            env.reset()
    n = 0
    c0 = time.process_time()
    t0 = time.perf_counter()
    while True:
        _, _, term, trunc, _ = env.step(actions[n % 4096])
        n += 1
        if term or trunc:
            env.reset()
        if n >= min_steps and time.perf_counter() - t0 >= seconds:
            break
    wall = time.perf_counter() - t0
    if cpu is not None:
        cpu.append(n / max(time.process_time() - c0, 1e-9))
    return n / wall


def vector_steps_per_s(n_envs: int, seconds: float, seed: int) -> tuple[float, float]:
    """(env-steps/s, reset time [s]) of the native vector env with N sub-envs."""
    venv = gym.make_vec(ENV_ID, num_envs=n_envs, vectorization_mode="vector_entry_point")
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1, 1, (4, n_envs, 4)).astype(np.float32)
    t0 = time.perf_counter()
    venv.reset(seed=seed)
    t_reset = time.perf_counter() - t0
    venv.step(actions[0])  # warm-up
    k = 0
    t0 = time.perf_counter()
    while True:
        venv.step(actions[k % 4])
        k += 1
        if k >= 2 and time.perf_counter() - t0 >= seconds:
            break
    return k * n_envs / (time.perf_counter() - t0), t_reset


def core_only_steps_per_s(n_envs: int, seconds: float, seed: int) -> float:
    """Craft-steps/s of the bare core call of one agent step, same sea: the env's own ``advance_final``
    (``n_substeps`` RK4 steps with the env's sea_sampling, and the end-state diagnostics)."""
    from hydrofoil_env.envs.hydrofoil_vector import HydrofoilVectorEnv
    from hydrofoil_env.sim.core import advance_final

    venv = HydrofoilVectorEnv(n_envs)
    venv.reset(seed=seed)
    b = venv.batch
    cfg = b.cfg
    x, aux, u = b.x.copy(), b.aux.copy(), b.u.copy()
    k = 0
    t0 = time.perf_counter()
    while True:
        t = np.full(n_envs, k * cfg.dt)
        advance_final(b.model, x, aux, u, b.sea.view, t, cfg.physics_dt, cfg.n_substeps, b.sea.zb, t + cfg.dt,
                      sea_sampling=cfg.sea_sampling)
        k += 1
        if k >= 2 and time.perf_counter() - t0 >= seconds:
            break
    return k * n_envs / (time.perf_counter() - t0)


def ppo_env_fraction(seed: int, total_timesteps: int) -> dict:
    """Fraction of PPO ``learn`` wall time spent in the env (8 envs, SB3 PPO defaults but n_steps=256)."""
    from stable_baselines3 import PPO

    from hydrofoil_env.envs.sb3_vec_env import HydrofoilSB3VecEnv

    class Timed(HydrofoilSB3VecEnv):
        env_time = 0.0

        def reset(self):
            t0 = time.perf_counter()
            out = super().reset()
            Timed.env_time += time.perf_counter() - t0
            return out

        def step_wait(self):
            t0 = time.perf_counter()
            out = super().step_wait()
            Timed.env_time += time.perf_counter() - t0
            return out

    venv = Timed(8)
    model = PPO("MlpPolicy", venv, n_steps=256, seed=seed, device="cpu", verbose=0)
    Timed.env_time = 0.0
    t0 = time.perf_counter()
    model.learn(total_timesteps)
    wall = time.perf_counter() - t0
    return {"ppo_env_time_fraction": Timed.env_time / wall, "ppo_wall_s": wall, "ppo_env_s": Timed.env_time,
            "ppo_timesteps": int(model.num_timesteps)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", metavar="PATH", help="write the results as JSON")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--seconds", type=float, default=5.0, help="measuring window per case [s]")
    ap.add_argument("--sizes", type=int, nargs="+", default=[64, 1024, 4096])
    ap.add_argument("--ppo-timesteps", type=int, default=4096)
    args = ap.parse_args(argv)

    res: dict = {"machine_cpus": os.cpu_count()}
    print("single env ...", file=sys.stderr)
    cpu: list[float] = []
    res["single_env_steps_per_s"] = steps_per_s(gym.make(ENV_ID), args.seconds, args.seed, cpu=cpu)
    res["pendulum_steps_per_s"] = steps_per_s(gym.make("Pendulum-v1"), args.seconds, args.seed, min_steps=1000,
                                              cpu=cpu)
    res["single_vs_pendulum"] = res["single_env_steps_per_s"] / res["pendulum_steps_per_s"]
    res["single_env_cpu_steps_per_s"], res["pendulum_cpu_steps_per_s"] = cpu
    res["single_vs_pendulum_cpu"] = cpu[0] / cpu[1]
    res["load_avg_1min"] = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    res["core_only_n1_steps_per_s"] = core_only_steps_per_s(1, args.seconds, args.seed)
    res["vector"] = []
    for n in args.sizes:
        print(f"vector N = {n} ...", file=sys.stderr)
        sps, t_reset = vector_steps_per_s(n, args.seconds, args.seed)
        core = core_only_steps_per_s(n, min(args.seconds, 2.0), args.seed) if n == max(args.sizes) else None
        res["vector"].append({"n": n, "env_steps_per_s": sps, "reset_s": t_reset, "core_only_steps_per_s": core})
    print("PPO ...", file=sys.stderr)
    res.update(ppo_env_fraction(args.seed, args.ppo_timesteps))

    print(f"{'case':<40} {'value':>14} {'target':>16}")
    print(f"{'single env steps/s (default kwargs)':<40} {res['single_env_steps_per_s']:>14.1f}")
    print(f"{'Pendulum-v1 steps/s':<40} {res['pendulum_steps_per_s']:>14.1f}")
    print(f"{'single / Pendulum':<40} {res['single_vs_pendulum']:>14.4f} {'>= 0.25':>16}")
    print(f"{'  same per CPU second of this process':<40} {res['single_vs_pendulum_cpu']:>14.4f}")
    print(f"{'  core alone (advance_final), n = 1':<40} {res['core_only_n1_steps_per_s']:>14.1f}")
    for row in res["vector"]:
        tgt = ">= 100000" if row["n"] == 4096 else ""
        print(f"{'vector env-steps/s, N = ' + str(row['n']):<40} {row['env_steps_per_s']:>14.1f} {tgt:>16}")
        if row["core_only_steps_per_s"] is not None:
            print(f"{'  core alone, N = ' + str(row['n']):<40} {row['core_only_steps_per_s']:>14.1f}")
    print(f"{'PPO env time fraction (8 envs)':<40} {res['ppo_env_time_fraction']:>14.3f} {'<= 0.10':>16}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(res, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
