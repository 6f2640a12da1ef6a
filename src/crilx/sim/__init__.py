"""The Meta-World simulator behind the 7-action discrete interface of the paper."""
