# Keep every real demonstration of the tasks learned so far (the upper bound; breaks the storage constraint).
name: rehearsal
