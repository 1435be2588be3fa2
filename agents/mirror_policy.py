"""A port/starboard mirror-equivariant actor-critic policy for stable-baselines3 (PPO).

The network's mean action and value are symmetrised over the craft's mirror
(:mod:`hydrofoil_env.envs.mirror`): ``mu(o) = (f(o) + M_a f(M_o o)) / 2`` and
``V(o) = (v(o) + v(M_o o)) / 2``. So ``mu(M_o o) = M_a mu(o)`` exactly: a flight at wave heading -h
is the mirror of the one at +h, whatever the weights, and every sample trains both sides. The
action noise is tied too: the port and starboard flaps share one log standard deviation.
Select it with ``policy: MirrorMlpPolicy`` in the hyperparameter YAML (``agents/hparams.py``).
"""

from __future__ import annotations

import numpy as np
import torch as th
from stable_baselines3.common.distributions import DiagGaussianDistribution
from stable_baselines3.common.policies import ActorCriticPolicy

from hydrofoil_env.envs.mirror import ACTION_MIRROR, OBS_MIRROR

__all__ = ["MirrorMlpPolicy"]


class MirrorMlpPolicy(ActorCriticPolicy):
    """``MlpPolicy`` with a mirror-equivariant mean action and a mirror-invariant value (see the module)."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        if not isinstance(self.action_dist, DiagGaussianDistribution) or self.action_space.shape != (4,):
            raise ValueError("MirrorMlpPolicy needs the env's 4-channel Box action space and a Gaussian policy")
        if self.observation_space.shape != (OBS_MIRROR[0].size,):
            raise ValueError(f"MirrorMlpPolicy needs the env's {OBS_MIRROR[0].size}-channel observations")
        for name, (src, sign) in (("obs", OBS_MIRROR), ("act", ACTION_MIRROR)):
            self.register_buffer(f"_m_{name}_src", th.as_tensor(src, dtype=th.long), persistent=False)
            self.register_buffer(f"_m_{name}_sign", th.as_tensor(sign, dtype=th.float32), persistent=False)
        # the action noise: one log std for both forward flaps (mirror pairs), one each for the others
        self._std_index = th.as_tensor(np.array([0, 0, 1, 2]), dtype=th.long)
        self.log_std = th.nn.Parameter(th.full((3,), float(self.log_std.detach()[0])), requires_grad=True)
        self.optimizer = self.optimizer_class(self.parameters(), lr=self.optimizer.param_groups[0]["lr"],
                                              **self.optimizer_kwargs)

    def _mirror(self, x: th.Tensor, which: str) -> th.Tensor:
        return x[..., getattr(self, f"_m_{which}_src")] * getattr(self, f"_m_{which}_sign").to(x.dtype)

    def _heads(self, obs: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """Symmetrised (mean action, value) for a batch of observations."""
        n = obs.shape[0]
        both = th.cat([obs, self._mirror(obs, "obs")], dim=0)
        features = self.extract_features(both)
        if self.share_features_extractor:
            latent_pi, latent_vf = self.mlp_extractor(features)
        else:
            latent_pi = self.mlp_extractor.forward_actor(features[0])
            latent_vf = self.mlp_extractor.forward_critic(features[1])
        mean = self.action_net(latent_pi)
        value = self.value_net(latent_vf)
        mean = 0.5 * (mean[:n] + self._mirror(mean[n:], "act"))
        value = 0.5 * (value[:n] + value[n:])
        return mean, value

    def _dist(self, mean: th.Tensor):
        return self.action_dist.proba_distribution(mean, self.log_std[self._std_index.to(mean.device)])

    def forward(self, obs: th.Tensor, deterministic: bool = False):
        """Actions, values and log-probabilities (as ``ActorCriticPolicy.forward``), symmetrised."""
        mean, values = self._heads(obs)
        distribution = self._dist(mean)
        actions = distribution.get_actions(deterministic=deterministic)
        log_prob = distribution.log_prob(actions)
        return actions.reshape((-1, *self.action_space.shape)), values, log_prob

    def evaluate_actions(self, obs: th.Tensor, actions: th.Tensor):
        """Values, log-probabilities and entropy of given actions, symmetrised."""
        mean, values = self._heads(obs)
        distribution = self._dist(mean)
        return values, distribution.log_prob(actions), distribution.entropy()

    def get_distribution(self, obs: th.Tensor):
        """The symmetrised action distribution."""
        return self._dist(self._heads(obs)[0])

    def predict_values(self, obs: th.Tensor) -> th.Tensor:
        """The symmetrised value."""
        return self._heads(obs)[1]
