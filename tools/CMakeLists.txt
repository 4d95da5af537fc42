# tools: see ARCHITECTURE.md
