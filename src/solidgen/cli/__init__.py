"""The `solidgen` command line: `main` (the typer app), `commands` (what each subcommand does),
`models` (loading .py models and mesh files) and `demo` (the showcase)."""
