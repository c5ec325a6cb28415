# module simulation: see docs/architecture.md
