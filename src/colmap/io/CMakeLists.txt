# module io: see docs/architecture.md
