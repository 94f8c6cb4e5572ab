# SPDX-License-Identifier: Apache-2.0
# Replaces the text between <!-- NAME:begin (SCRIPT) --> and <!-- NAME:end --> in a doc
# with a generated table: the bench scripts' way of keeping figures in docs script-made.
#   python3 bench/splice_docs.py DOC TABLE_FILE NAME SCRIPT
import sys

docs, table_file, name, script = sys.argv[1:5]
table = open(table_file).read()
text = open(docs).read()
begin, end = f"<!-- {name}:begin ({script}) -->\n", f"<!-- {name}:end -->"
i, j = text.index(begin) + len(begin), text.index(end)
open(docs, "w").write(text[:i] + table + text[j:])
