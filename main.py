"""Start the Dürer test bed: python main.py [MODEL] [options]; see app/cli.py or
python main.py --help."""

import sys

from app.cli import main

if __name__ == "__main__":
    sys.exit(main())
