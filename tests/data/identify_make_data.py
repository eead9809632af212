#!/usr/bin/env python3
"""Writes the tiny broken or degenerate logs used by ../e2e/identify.cmake, each with one fault.

identify_empty.csv        zero bytes
identify_header_only.csv  't,v,u' and nothing else
identify_nan.csv          'NaN' in column u (3), line 5, after a comment line
identify_text.csv         '1.2.3' in column v (2), line 4
identify_time.csv         t goes back from 0.5 to 0.3 on line 8
identify_short.csv        3 data rows (identify needs 10)
identify_still.csv        the input moves, the output is constant: nothing identifiable
Run it in this folder: python3 identify_make_data.py
"""


def write(name, text):
    with open(name, "w", newline="\n") as f:
        f.write(text)


write("identify_empty.csv", "")
write("identify_header_only.csv", "t,v,u\n")
write("identify_nan.csv", "# NaN in row 3\nt,v,u\n0,0,0\n0.1,1,0.5\n0.2,2,NaN\n")
write("identify_text.csv", "t,v,u\n0,0,0\n0.1,1,1\n0.2,1.2.3,2\n")
write("identify_short.csv", "t,v,u\n0,0,0\n0.1,1,1\n0.2,2,2\n")
rows = ["t,v,u"] + [f"{i*0.1:.1f},{i},0" for i in range(6)] + ["0.3,6,0"] + [f"{0.6+i*0.1:.1f},{i},0" for i in range(6)]
write("identify_time.csv", "\n".join(rows) + "\n")
rows = ["t,v,u"] + [f"{i*0.01:.2f},{(i%20)*0.5},1.25" for i in range(40)]
write("identify_still.csv", "\n".join(rows) + "\n")
