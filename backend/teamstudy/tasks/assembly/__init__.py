"""The Chaski study's task (``assembly-v1``): a person builds three structures from bags of parts
that either teammate fetches, under the paper's four rules, on a server-owned timeline."""
