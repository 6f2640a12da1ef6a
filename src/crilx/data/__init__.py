"""Demonstrations: the verified on-disk store, expert collection, imports, splits and a viewer.

Import from the modules (`crilx.data.store`, `.collect`, `.importers`, `.split`, `.seeds`,
`.show`); nothing is re-exported here, so that `crilx.data.collect` stays the module and
importing one piece does not import the others.
"""
