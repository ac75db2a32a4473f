"""An online POMDP policy for the shape sorter: POMCP (pomdp-py) over the abstract world's model.

``config`` holds the typed configuration (light: no pomdp-py import), ``particles`` the
belief as particles drawn from the project's own Gaussian/Sinkhorn belief, ``model`` the
generative model over macro-actions and the domain rollout policy, ``policy`` the
decision the executive asks for at every step. docs/pomdp.md describes the action set,
the observations, the rewards and the rollouts.
"""
