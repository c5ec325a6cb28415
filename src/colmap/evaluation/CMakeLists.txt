# module evaluation: see docs/architecture.md
