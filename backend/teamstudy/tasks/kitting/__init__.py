"""The kitting task of the Tercio study (``kitting-v1``): fetch and build part kits with a co-leader."""
