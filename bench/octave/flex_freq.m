function flex_freq(dir, npts)
  % Octave side of bench_flex: freqresp of the 3 x 3 loop channels of the flexible example's
  % exported openloop.m on NPTS log-spaced points over 1e-4..316 rad/s (best of 2); prints the
  % time per point.
  pkg load control;
  cd(dir);
  [A, B, C, D] = openloop();
  sys = ss(A, B(:, 1:3), C(1:3, :), D(1:3, 1:3));
  w = logspace(-4, 2.5, npts);
  best = inf;
  for k = 1:2
    tic; H = freqresp(sys, w); e = toc;
    best = min(best, e);
  end
  printf('octave_freqresp_seconds %.6f\n', best);
  printf('octave_freqresp_per_point %.9f\n', best / npts);
end
