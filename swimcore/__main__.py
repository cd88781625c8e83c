import sys

try:
    from .cli import main
except KeyboardInterrupt:  # Ctrl-C while the CLI loads: exit 130, no traceback
    print("python -m swimcore: interrupted", file=sys.stderr)
    sys.exit(130)

sys.exit(main())
