import sys

from trilayer_sweep.cli import main

sys.exit(main())
