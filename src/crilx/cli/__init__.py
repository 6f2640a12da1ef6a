"""Command-line entry points: `crilx` (train), `crilx-data` (demonstrations), `crilx-report`."""
