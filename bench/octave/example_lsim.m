function example_lsim(dir)
  % Octave side of bench_example_sim: lsim of the example's exported closedloop.m on the 40 s /
  % 5 ms grid. Reads T.txt, U.txt from DIR, times lsim (best of 3), writes Y_octave.txt.
  pkg load control;
  cd(dir);
  [A, B, C, D] = closedloop();
  sys = ss(A, B, C, D);
  t = load('T.txt'); u = load('U.txt');
  best = inf;
  for k = 1:3
    tic; y = lsim(sys, u, t); e = toc;
    best = min(best, e);
  end
  save('-ascii', '-double', 'Y_octave.txt', 'y');
  printf('octave_lsim_seconds %.6f\n', best);
end
