"""The thin typer layer: one module per subcommand, each wiring a library call to artifacts."""
