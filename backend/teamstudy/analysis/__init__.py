"""``teamstudy analyze``: the papers' analyses of an export folder, as an HTML report and the CSV
tables behind it.

The package sits above the export (it reads the exported CSVs and configuration snapshots, never
the database) and reaches tasks only through their plug-ins' ``analysis`` declarations.
"""
