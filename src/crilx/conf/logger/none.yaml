# Local files only (metrics.jsonl, results.json).
name: none
