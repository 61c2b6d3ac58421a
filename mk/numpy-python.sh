# numpy-python.sh -- sourced by the Python tests and benches: PY, a python3
# with numpy (PYTHON if it has one, else Debian's /usr/bin/python3, else the
# first python3 on PATH), or empty when there is none.
PY=
for p in ${PYTHON:-} /usr/bin/python3 python3; do
    if command -v "$p" >/dev/null 2>&1 && "$p" -c 'import numpy' 2>/dev/null; then
        PY=$p
        break
    fi
done
