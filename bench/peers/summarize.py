"""Reads RESULT lines (stdin) and prints the throughput table and propsense's ratios to peers."""
import sys

PEERS = ["fann", "pytorch", "sklearn", "numpy"]


def main():
    results = {}
    probes = {}
    for line in sys.stdin:
        if not line.startswith("RESULT"):
            continue
        fields = dict(kv.split("=", 1) for kv in line.split()[1:])
        if "gflops" in fields:
            probes[fields["impl"]] = float(fields["gflops"])
            continue
        key = (fields["net"], int(fields["rows"]))
        results.setdefault(key, {})[fields["impl"]] = float(fields["samples_per_s"])
    names = {"gemm_probe": "Eigen dgemm (this build)", "fma_peak": "FMA peak (1 core)",
             "numpy_dgemm": "numpy/OpenBLAS dgemm"}
    print()
    for impl, gflops in probes.items():
        print(f"probe {names.get(impl, impl)}: {gflops:.2f} GFLOP/s")
    print("\nsamples x epochs per second (full-batch gradient, one thread)")
    header = f"{'net':8} {'rows':>8} {'propsense':>11} " + " ".join(f"{p:>10}" for p in PEERS)
    print(header + f" {'vs fastest peer':>16}")
    for (net, rows), r in sorted(results.items()):
        ours = r.get("propsense")
        cells = " ".join(f"{r[p]:10.3g}" if p in r else f"{'-':>10}" for p in PEERS)
        present = [r[p] for p in PEERS if p in r]
        ratio = f"{ours / max(present):15.2f}x" if ours and present else f"{'-':>16}"
        print(f"{net:8} {rows:8d} {ours or 0:11.3g} {cells} {ratio}")
    print("\npropsense / peer")
    for (net, rows), r in sorted(results.items()):
        ours = r.get("propsense")
        if ours:
            ratios = " ".join(f"{p}={ours / r[p]:.2f}x" for p in PEERS if p in r)
            print(f"{net:8} {rows:8d} {ratios}")


if __name__ == "__main__":
    main()
