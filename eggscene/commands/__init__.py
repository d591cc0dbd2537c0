"""Subcommands of the `eggscene` command line, one module each."""
