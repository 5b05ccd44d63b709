function flex_lsim(dir)
  % Octave side of bench_flex: lsim of the flexible example's exported closedloop.m on the 40 s /
  % 5 ms grid (T.txt, U.txt in DIR); best of 2, wall and CPU time; writes Y_octave.txt.
  pkg load control;
  cd(dir);
  [A, B, C, D] = closedloop();
  sys = ss(A, B, C, D);
  t = load('T.txt'); u = load('U.txt');
  best = inf; bestc = inf;
  for k = 1:2
    c0 = cputime; tic; y = lsim(sys, u, t); e = toc; c = cputime - c0;
    if e < best, best = e; bestc = c; end
  end
  save('-ascii', '-double', 'Y_octave.txt', 'y');
  printf('octave_lsim_seconds %.6f\noctave_lsim_cpu %.6f\n', best, bestc);
end
