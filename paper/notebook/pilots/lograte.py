"""Minutes per generation and env steps/s of trainer logs over one clock window (pilot P11):

    python3 paper/notebook/pilots/lograte.py HH:MM:SS HH:MM:SS logs/train/MODE/seedS.log ...

Counts the generations whose log line falls in the window and follows the generation before it (a
new attempt's first line does not count), and the env steps they added.
"""

import re
import sys
from datetime import datetime

LINE = re.compile(r"(\d\d:\d\d:\d\d) gen (\d+)/\d+ .* steps (\d+)")


def main() -> None:
    t0, t1 = sys.argv[1], sys.argv[2]
    minutes = (datetime.strptime(t1, "%H:%M:%S") - datetime.strptime(t0, "%H:%M:%S")).seconds / 60
    for path in sys.argv[3:]:
        gens = steps = 0
        prev = None
        with open(path) as fh:
            for line in fh:
                m = LINE.match(line)
                if not m:
                    continue
                stamp, g, s = m.group(1), int(m.group(2)), int(m.group(3))
                if t0 <= stamp <= t1 and prev and g == prev[0] + 1:
                    gens += 1
                    steps += s - prev[1]
                prev = (g, s)
        print(f"{path}: {gens} generations in {minutes:.1f} min: {minutes / max(gens, 1):.4f} min a generation, "
              f"{steps / (minutes * 60):.0f} env steps/s")


if __name__ == "__main__":
    main()
