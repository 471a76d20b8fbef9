"""Start the Duerer test bed.  Until the window lands, print the cube's drawing."""

import sys

import durer_core as dc


def main(argv=None) -> int:
    d = dc.render(dc.cube())
    print(f"{'vertex':>6}  {'X mm':>10}  {'Y mm':>10}")
    for i, (x, y) in zip(d.dot_vertices, d.dots):
        print(f"{i:>6}  {x:>10.4f}  {y:>10.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
