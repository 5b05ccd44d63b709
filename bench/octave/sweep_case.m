function sweep_case(dir, ncases)
  % Octave side of bench_sweep: the per-case work of a margins-only dispersion case of the
  % example, as a plain loop: for the nominal and the engine-9-out open-loop systems (A*.txt ...
  % written by bench_sweep; the model is NOT rebuilt here), each of the 3 loops opened with the
  % other two closed, its response on logspace(-4, 2.5, 25000) and margin (control 3.4 has no
  % allmargin). Prints the time of
  % one case (best of NCASES repetitions).
  pkg load control;
  cd(dir);
  w = logspace(-4, 2.5, 25000);
  sys = {};
  for name = {'nominal', 'engine9'}
    A = load(['A_' name{1} '.txt']); B = load(['B_' name{1} '.txt']);
    C = load(['C_' name{1} '.txt']); D = load(['D_' name{1} '.txt']);
    sys{end + 1} = -ss(A, B(:, 1:3), C(1:3, :), D(1:3, 1:3));  % L = -G (u = +y closure)
  end
  best = inf; bestCpu = inf;
  for rep = 1:ncases
    tic; c0 = cputime;
    for s = 1:numel(sys)
      L = sys{s};
      for i = 1:3
        K = eye(3); K(i, i) = 0;            % the other two loops closed
        T = feedback(L, K);
        Li = T(i, i);
        H = freqresp(Li, w);
        [gm, pm, wpc, wgc] = margin(Li);
      end
    end
    best = min(best, toc); bestCpu = min(bestCpu, cputime - c0);
  end
  printf('octave_case_seconds %.6f\n', best);
  printf('octave_case_cpu_seconds %.6f\n', bestCpu);
  printf('octave_last_pm %.6f\n', pm);
end
