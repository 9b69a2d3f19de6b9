"""CPU seconds of a process tree from /proc (Linux), for benchmarks measured on a shared machine:
a real-time factor alone cannot be interpreted when other work loads the CPU; the CPU time each
process spent per simulated second can."""
import os

_TICK = os.sysconf('SC_CLK_TCK')


def _stat(pid):
    """(ppid, utime + stime [s]) of ``pid`` (all its threads), or None when it is gone."""
    try:
        with open(f'/proc/{pid}/stat') as f:
            s = f.read()
    except OSError:
        return None
    fields = s[s.rindex(')') + 2:].split()   # after "pid (comm) "; comm may contain spaces
    return int(fields[1]), (int(fields[11]) + int(fields[12])) / _TICK


def label(pid):
    """A readable name: the ROS node name (__name:=) or the executable, plus the pid."""
    try:
        with open(f'/proc/{pid}/cmdline', 'rb') as f:
            argv = [a.decode(errors='replace') for a in f.read().split(b'\0') if a]
    except OSError:
        return f'? [{pid}]'
    for a in argv:
        if a.startswith('__name:='):
            ns = next((b[len('__ns:='):] for b in argv if b.startswith('__ns:=')), '/')
            return f'{ns.rstrip("/")}/{a[len("__name:="):]}'
    exe = next((os.path.basename(a) for a in argv if not a.startswith('-') and 'python' not in a), '?')
    return exe


def tree(root):
    """The pids of ``root`` and all its descendants."""
    parent = {}
    for d in os.listdir('/proc'):
        if d.isdigit():
            st = _stat(int(d))
            if st:
                parent[int(d)] = st[0]
    out, frontier = {root}, [root]
    while frontier:
        p = frontier.pop()
        kids = [c for c, pp in parent.items() if pp == p and c not in out]
        out.update(kids)
        frontier.extend(kids)
    return sorted(out)


def cpu(root):
    """{pid: (label, CPU seconds so far)} over the tree of ``root``."""
    out = {}
    for pid in tree(root):
        st = _stat(pid)
        if st:
            out[pid] = (label(pid), st[1])
    return out


def per_sim_second(before, after, sim_seconds):
    """[(label, CPU s per sim s)] of the processes present in both samples, largest first."""
    rows = [(after[p][0], (after[p][1] - before[p][1]) / sim_seconds) for p in after if p in before]
    return sorted(rows, key=lambda r: -r[1])


def load_average():
    with open('/proc/loadavg') as f:
        return tuple(float(x) for x in f.read().split()[:3])
