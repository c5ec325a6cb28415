# module cli: see docs/architecture.md
