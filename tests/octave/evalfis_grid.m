% Writes Octave's evalfis outputs for a two-input .fis on a grid of step 0.25 over [1, 10]²,
% one row per point: x1 x2 y1 y2 … (%.17g). Regenerates the golden file the unit test reads:
%   octave --no-gui -q tests/octave/evalfis_grid.m FILE.fis > FILE.evalfis.txt
pkg load fuzzy-logic-toolkit
args = argv();
fis = readfis(args{1});
[a, b] = meshgrid(1:0.25:10, 1:0.25:10);
x = [a(:) b(:)];
y = evalfis(x, fis);
printf('# Octave %s, fuzzy-logic-toolkit: evalfis of %s on a 0.25 grid\n', version(), fis.name);
for i = 1:rows(x)
  printf('%s\n', strtrim(sprintf('%.17g ', x(i, :), y(i, :))));
end
