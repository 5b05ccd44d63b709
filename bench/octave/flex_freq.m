function flex_freq(dir, npts)
  % Octave side of bench_flex: freqresp of the 3 x 3 loop channels of the flexible example's
  % exported openloop.m on NPTS log-spaced points over 1e-4..316 rad/s (best of 2); prints the
  % CPU time per point.
  pkg load control;
  cd(dir);
  [A, B, C, D] = openloop();
  sys = ss(A, B(:, 1:3), C(1:3, :), D(1:3, 1:3));
  w = logspace(-4, 2.5, npts);
  best = inf; bestc = inf;
  for k = 1:2
    c0 = cputime; tic; H = freqresp(sys, w); e = toc; c = cputime - c0;
    if e < best, best = e; bestc = c; end
  end
  printf('octave_freqresp_seconds %.6f\n', best);
  printf('octave_freqresp_per_point %.9f\n', bestc / npts);
end
