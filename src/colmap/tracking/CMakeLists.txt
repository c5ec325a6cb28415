# module tracking: see docs/architecture.md
