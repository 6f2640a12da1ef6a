# Your own demonstrations, brought in with `crilx-data import SRC --task NAME`; list their names here or override
# with task_sequence.tasks=[a,b,c].
name: imported
tasks: []
limit: null
