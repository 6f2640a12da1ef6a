"""`make bench`: throughput of every hot path, each beside the limit it should approach, measured in one run."""
