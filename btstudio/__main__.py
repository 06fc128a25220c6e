"""`python -m btstudio` is the same as the `btstudio` command."""

from btstudio.cli.main import main

raise SystemExit(main())
