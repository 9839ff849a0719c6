import sys

from evapsph.cli import main

sys.exit(main())
