from eggscene.cli import main

raise SystemExit(main())
