"""sphv's verification harness: every physics module against an independent reference."""
