"""The manipulation program language (paper §IV): grammar, compiler, checker, interpreter.

Entry points for other stages:

- :func:`maintplan_cli.dsl.compiler.compile_program` / ``compile_text``: sequence +
  mpset (+ paths, beliefs) -> program (AST / canonical text);
- :func:`maintplan_cli.dsl.checker.check_program` / ``check_file``: parse and validate,
  returning issues with 1-based positions; ``render_issues`` formats them;
- :func:`maintplan_cli.dsl.formatter.format_program`: canonical layout;
- :func:`maintplan_cli.dsl.interpreter.interpret`: statements -> skill primitives (a trace),
  with :func:`maintplan_cli.dsl.dryrun.make_replayer` for ``--dry-run``;
- :mod:`maintplan_cli.dsl.service`: the file-level operations behind ``compile-dsl``.
"""
