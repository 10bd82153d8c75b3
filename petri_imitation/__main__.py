"""``python -m petri_imitation``: the same command line as ``petri-imitation`` (part of the CLI layer)."""

from petri_imitation.cli.main import main

if __name__ == "__main__":
    raise SystemExit(main())
