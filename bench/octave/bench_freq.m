% Octave counterpart of bench/bench_freq.cpp: times freqresp on the same matrices and grid (written
% by bench_freq into MAXQ_BENCH_OUT), checks agreement with our response and prints the ratio.
% Run through tools/bench.sh (OPENBLAS_NUM_THREADS=1 and the glibc malloc settings of the oracle
% notes, section 1.3).
1;  % script file
function s = ifelse_str(c, a, b)
  if c, s = a; else s = b; end
end
pkg load control;
d = getenv('MAXQ_BENCH_OUT'); if isempty(d), d = 'bench-out'; end
res = fopen(fullfile(d, 'bench_freq_octave.txt'), 'w');
ours = struct();
fid = fopen(fullfile(d, 'bench_freq_results.txt'), 'r');
while true
  l = fgetl(fid); if ~ischar(l), break; end
  t = regexp(l, '^(\w+) = (.*)$', 'tokens'); if ~isempty(t), ours.(t{1}{1}) = str2double(t{1}{2}); end
end
fclose(fid);

fid = fopen(fullfile(d, 'freq100_w.bin'), 'r'); w = fread(fid, Inf, 'double')'; fclose(fid);
sys = ss(load(fullfile(d, 'freq100_A.txt')), load(fullfile(d, 'freq100_B.txt')), load(fullfile(d, 'freq100_C.txt')), zeros(3));
times = []; cpus = [];
for r = 1:2
  c0 = cputime; tic; H = freqresp(sys, w); times(end+1) = toc; cpus(end+1) = cputime - c0;
end
fid = fopen(fullfile(d, 'freq100_ours.bin'), 'r'); F = fread(fid, [18, Inf], 'double'); fclose(fid);
N = numel(w); G = reshape(F(1:9, :) + 1i * F(10:18, :), 3, 3, N);
err = 0;
for k = 1:N
  Hk = H(:, :, k); err = max(err, max(abs(Hk(:) - reshape(G(:, :, k), [], 1))) / max(abs(Hk(:))));
end
tO = min(times);
printf('## Octave %s, control %s, same run\n', version(), getfield(ver('control'), 'Version'));
printf('| operation | Octave s (runs) | ours s | ratio |\n|---|---|---|---|\n');
printf('| freqresp n=100 3x3 25,000 pts | %s | %.4g (Schur, all threads) | %.1fx |\n', mat2str(times, 4), ours.ours_freq100_schur_all_s, tO / ours.ours_freq100_schur_all_s);
printf('| same, ours 1 thread | | %.4g | %.1fx |\n', ours.ours_freq100_schur_1_s, tO / ours.ours_freq100_schur_1_s);
printf('| same, ours Hessenberg 1 thread | | %.4g | %.1fx |\n', ours.ours_freq100_hess_1_s, tO / ours.ours_freq100_hess_1_s);
printf('| CPU time (less sensitive to other load), freqresp | %s | %.4g (Schur, 1 thread) | %.1fx |\n', mat2str(cpus, 4), ours.ours_freq100_schur_1_cpu_s, min(cpus) / ours.ours_freq100_schur_1_cpu_s);
printf('| CPU time, ours Hessenberg 1 thread | | %.4g | %.1fx |\n', ours.ours_freq100_hess_1_cpu_s, min(cpus) / ours.ours_freq100_hess_1_cpu_s);
fprintf(res, 'octave_freq100_cpu_s = %.9g\n', min(cpus));
printf('agreement with Octave freqresp: max normwise relative difference %.3g (target <= 1e-9)\n\n', err);
fprintf(res, 'octave_freq100_s = %.9g\noctave_vs_ours_rel = %.9g\nratio_schur_all = %.9g\n', tO, err, tO / ours.ours_freq100_schur_all_s);

tic; [gm, pm, wcg, wcp] = margin(sys(1, 1)); tm = toc;
printf('Octave margin(sys(1,1)) (polynomial method, positive PM only): %.3g s -> gm %.4g pm %.4g wcg %.4g wcp %.4g; ours %.3g s\n\n', tm, gm, pm, wcg, wcp, ours.ours_margins_loop2_s);

printf('## Scaling: Octave freqresp, 3x3 (n >= 200 on a subsample, scaled to 25,000 points)\n');
printf('| n | points timed | Octave s (25,000 pts) | ours Schur all threads s | ratio |\n|---|---|---|---|---|\n');
for n = [50 100 200 400 800]
  s = ss(load(fullfile(d, sprintf('scale%d_A.txt', n))), load(fullfile(d, sprintf('scale%d_B.txt', n))), load(fullfile(d, sprintf('scale%d_C.txt', n))), zeros(3));
  if n <= 100, np = 25000; elseif n == 200, np = 2500; elseif n == 400, np = 500; else np = 100; end
  ws = w(round(linspace(1, N, np)));
  tic; Hs = freqresp(s, ws); t = toc * 25000 / np;
  o = ours.(sprintf('ours_scale%d_schur_all_s', n));
  printf('| %d | %d | %.4g%s | %.4g | %.0fx |\n', n, np, t, ifelse_str(np < 25000, ' (extrapolated)', ''), o, t / o);
  fprintf(res, 'octave_scale%d_s = %.9g\n', n, t);
end
fclose(res);
