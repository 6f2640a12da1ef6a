# Images drawn in code: a dot to chase on a coloured background per task. For tests and quick checks of the loop.
name: synthetic
tasks: [synth-red, synth-green, synth-blue, synth-yellow]
limit: null
