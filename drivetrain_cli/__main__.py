"""python -m drivetrain_cli"""

from .cli import main

main()
