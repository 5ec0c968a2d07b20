"""Output: snapshots, the resolved case, summary and log (DESIGN §3.3)."""
