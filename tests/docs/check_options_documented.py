#!/usr/bin/python3
"""Every option that `ogrfocusline --help` lists has an `.. option::` entry in
docs/ogrfocusline.rst and appears in the built manual page.

    check_options_documented.py <ogrfocusline> <ogrfocusline.rst> <ogrfocusline.1>
"""
import re
import subprocess
import sys


def main(argv):
    binary, rst_path, man_path = argv[1:4]
    usage = subprocess.run([binary, "--help"], capture_output=True, text=True,
                           check=True).stdout
    options = sorted(set(re.findall(r"(?<![\w-])(--?[a-z][a-z_-]*)", usage.split("\n\n")[0])))
    with open(rst_path, encoding="utf-8") as fh:
        rst = fh.read()
    documented = set()
    for line in re.findall(r"^\.\. option:: (.*)$", rst, re.M):
        for name in line.split(","):
            documented.add(name.strip().split(" ")[0])
    with open(man_path, encoding="utf-8") as fh:
        man = fh.read().replace("\\-", "-")
    missing = [o for o in options if o not in documented]
    not_in_man = [o for o in options if o not in man]
    if len(options) < 25:
        print("found only %d options in --help: %s" % (len(options), options))
        return 1
    if missing or not_in_man:
        print("options without an '.. option::' entry: %s" % missing)
        print("options missing from the manual page: %s" % not_in_man)
        return 1
    print("%d options, all documented" % len(options))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
