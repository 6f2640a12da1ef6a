"""crilx: continual robot imitation learning with generative replay of whole trajectories."""

__version__ = "0.1.0"
