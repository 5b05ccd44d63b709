function sim_lsim(dir)
  % Octave side of bench_sim: lsim of the 100-state 3x3 system on the 40 s / 5 ms grid.
  % Reads A,B,C,D,T,U (ASCII, 17 digits) from DIR, times lsim (best of 3), writes Y_octave.txt.
  pkg load control;
  A = load(fullfile(dir, 'A.txt')); B = load(fullfile(dir, 'B.txt'));
  C = load(fullfile(dir, 'C.txt')); D = load(fullfile(dir, 'D.txt'));
  t = load(fullfile(dir, 'T.txt')); u = load(fullfile(dir, 'U.txt'));
  sys = ss(A, B, C, D);
  best = inf;
  for k = 1:3
    tic; y = lsim(sys, u, t); e = toc;
    best = min(best, e);
  end
  save('-ascii', '-double', fullfile(dir, 'Y_octave.txt'), 'y');
  printf('octave_lsim_seconds %.6f\n', best);
end
