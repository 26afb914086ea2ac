#!/usr/bin/env python3
"""Regenerates the bad-input table of docs/bad-input.md from the messages tests/test_bad_input.cpp records.

    build/tests/test_cli --gtest_filter='Table/*' --gtest_output=xml:/tmp/bad.xml
    python3 scripts/bad_input_table.py /tmp/bad.xml docs/bad-input.md
"""
import re
import sys
import xml.etree.ElementTree as ET

KINDS = {"scene": "scene YAML", "ros": "ROS map YAML + image", "mesh": "mesh file", "robot": "robot YAML",
         "fis": "`.fis` rules", "cli": "command line", "band": "command line", "sdf": "SDF world"}


def table(xml_path):
    rows = ["| input | case | message (exit 2) |", "|---|---|---|"]
    for case in ET.parse(xml_path).iter("testcase"):
        name = case.get("name").split("/")[-1]
        lines = [p.get("value") for p in case.iter("property") if p.get("name") == "message"][0].split("\n")
        # faultnav's own line; a library it calls (sdformat) may print before it
        message = next((line for line in lines if line.startswith("faultnav: ")), lines[0])
        message = re.sub(r"/tmp/faultnav_bad_input_[a-z0-9_]+/", "", message)
        message = re.sub(r"/\S*/((maps|robot)/\w+\.yaml)", r"\1", message).replace("faultnav: ", "").replace("|", "\\|")
        rows.append(f"| {KINDS[name.split('_')[0]]} | `{name}` | {message} |")
    return "\n".join(rows) + "\n"


def main():
    xml_path, readme_path = sys.argv[1], sys.argv[2]  # the page holding the table
    readme = open(readme_path, encoding="utf-8").read()
    start = readme.index("| input | case | message (exit 2) |")
    end = readme.find("\n\n", start)
    end = len(readme) if end < 0 else end + 1  # the table may end the file
    updated = readme[:start] + table(xml_path) + readme[end:]  # built before the file is opened for writing
    open(readme_path, "w", encoding="utf-8").write(updated)


if __name__ == "__main__":
    main()
