import sys, time
from petri_imitation.pnml import load
from petri_imitation.analysis.symbolic.space import symbolic_state_space
for path in sys.argv[1:]:
    net = load(path)
    t=time.perf_counter()
    s = symbolic_state_space(net)
    t1=time.perf_counter()
    print(net.id, s.complete, s.stop_reason, s.n_states, len(s.rounds), round(t1-t,2), round(time.perf_counter()-t1,2), s.reachable.dag_size, s.peak_bytes>>20)
