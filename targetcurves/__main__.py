import sys

from targetcurves.cli import main

sys.exit(main())
