% test_dampspec.m: the MEX gateway gives the numbers the command line gives: every field of
% dampspec(COMMAND, struct(...)) equals the CLI's --json for the same options, decoded by Octave's
% jsondecode, texts exactly, numbers to rounding (|a - b| <= 1e-11 |b| + 1e-14). Not bit for bit: inside
% Octave the same library code gives results a few ulp apart (up to 5e-12 relative, on small shares),
% because GSL's cblas_* calls bind to Octave's OpenBLAS, which the process loaded first (with GSL's own
% cblas preloaded, LD_PRELOAD=libgslcblas.so.0, what remains is at most 3e-16); round-off zeros (1e-31
% energy shares) differ in every digit, hence the absolute part. A design search follows every digit of
% its evaluations, so under OpenBLAS it can end at another point (1999.84 instead of 1998.23 N s/m on the
% Pareto case below); ctest runs this file with GSL's cblas preloaded, where design equals the CLI. Channels' extremes equal the JSON
% summary's exactly; errors carry the library's parameter. Run by ctest (octave_mex) as
%   octave-cli --eval "addpath(MEXDIR); cd(THIS_DIR); test_dampspec(CLI)"
function test_dampspec(cli)
  n = 0;
  n = n + check('modes', struct(), {}, cli);
  n = n + check('modes', struct('model', 'half-roll', 'rebound', '3000,1200,0.1', 'compression', '1500,700,0.1'), ...
                {'--model', 'half-roll', '--rebound', '3000,1200,0.1', '--compression', '1500,700,0.1'}, cli);
  n = n + check('frf', struct('model', 'half-roll', 'phase', 'anti', 'fmin', 0.5, 'fmax', 15, 'points', 50), ...
                {'--model', 'half-roll', '--phase', 'anti', '--fmin', '0.5', '--fmax', '15', '--points', '50'}, cli);
  n = n + check('simulate', struct('step', 0.05, 'rebound', '3000,1200,0.1', 'compression', '1500,800,0.1', ...
                                   'duration', 3), ...
                {'--step', '0.05', '--rebound', '3000,1200,0.1', '--compression', '1500,800,0.1', '--duration', '3'}, cli);
  n = n + check('sweep', struct('sweep', '0.5:15:30', 'velocity', 0.1), {'--sweep', '0.5:15:30', '--velocity', '0.1'}, cli);
  n = n + check_design(struct('step', 0.05, 'duration', 3, 'rate', 200, 'free', 'cs=1000:4000', ...
                              'target', 'body.overshoot_pct <= 40', 'minimize', 'body.peak_acceleration', ...
                              'budget', 30), ...
                       {'--step', '0.05', '--duration', '3', '--rate', '200', '--free', 'cs=1000:4000', ...
                        '--target', '''body.overshoot_pct <= 40''', '--minimize', 'body.peak_acceleration', ...
                        '--budget', '30'}, cli);
  n = n + check_design(struct('step', 0.05, 'duration', 3, 'rate', 200, 'rebound', '3000,1200,0.1', ...
                              'compression', '1500,800,0.1', ...
                              'free', {{'hs_rebound=500:2000', 'ls_compression=800:3000'}}, ...
                              'target', 'body.overshoot_pct <= 45', ...
                              'pareto', {{'body.peak_acceleration', 'body.settling_time'}}, 'points', 3, ...
                              'budget', 40, 'seed', 3, 'spec_velocities', [0.1 0.3 1]), ...
                       {'--step', '0.05', '--duration', '3', '--rate', '200', '--rebound', '3000,1200,0.1', ...
                        '--compression', '1500,800,0.1', '--free', 'hs_rebound=500:2000', '--free', ...
                        'ls_compression=800:3000', '--target', '''body.overshoot_pct <= 45''', '--pareto', ...
                        'body.peak_acceleration,body.settling_time', '--points', '3', '--budget', '40', ...
                        '--seed', '3', '--spec-velocities', '0.1,0.3,1'}, cli);
  s = dampspec('simulate', struct('sweep', '0.5:10:10', 'amplitude', 0.01, 'duration', 12));
  assert(max(s.channels.body_displacement) == s.summary.body_displacement.max, 'channel max vs summary');
  assert(min(s.channels.body_displacement) == s.summary.body_displacement.min, 'channel min vs summary');
  try
    dampspec('modes', struct('ms', -5));
    error('test:noerror', 'ms = -5 was accepted');
  catch e
    assert(strcmp(e.identifier, 'dampspec:m_s'), ['identifier ', e.identifier]);
  end
  global worst_rel;
  printf('octave: %d results equal the CLI''s --json to rounding (largest relative difference %.3g)\n', n, worst_rel);
end

function n = check(cmd, opt, args, cli)
  r = dampspec(cmd, opt);
  r = rmfield_if(r, {'channels', 'units'});
  line = sprintf(' %s', args{:});
  [st, text] = system(sprintf('%s %s%s --json', cli, cmd, line));
  assert(st == 0, sprintf('%s%s failed: %s', cmd, line, text));
  same(r, jsondecode(text), cmd);
  n = 1;
end

% design: as check, without solver.wall_s (the one wall-clock number of the document); the CLI exits 3
% when the targets cannot all be met and still prints the document.
function n = check_design(opt, args, cli)
  r = dampspec('design', opt);
  line = sprintf(' %s', args{:});
  [st, text] = system(sprintf('%s design%s --json', cli, line));
  assert(st == 0 || st == 3, sprintf('design%s failed: %s', line, text));
  b = jsondecode(text);
  r.solver = rmfield(r.solver, 'wall_s');
  b.solver = rmfield(b.solver, 'wall_s');
  same(r, b, 'design');
  n = 1;
end

function r = rmfield_if(r, names)
  for k = 1:numel(names)
    if isfield(r, names{k})
      r = rmfield(r, names{k});
    end
  end
end

% a (from the gateway) equals b (jsondecode of the CLI's text); path names the place of a difference.
function same(a, b, path)
  if iscell(a)
    assert(numel(a) == numel(b), [path, ': length']);
    for k = 1:numel(a)
      if iscell(b), bk = b{k}; else, bk = b(k); end
      same(a{k}, bk, sprintf('%s{%d}', path, k));
    end
  elseif isstruct(a)
    fa = fieldnames(a);
    assert(isstruct(b) && numel(fa) == numel(fieldnames(b)), [path, ': fields']);
    for k = 1:numel(fa)
      assert(isfield(b, fa{k}), [path, '.', fa{k}, ' missing in the CLI''s JSON']);
      same(a.(fa{k}), b.(fa{k}), [path, '.', fa{k}]);
    end
  elseif ischar(a) && numel(path) > 5 && strcmp(path(end-4:end), '.spec')
    % a damper SPEC prints every digit of its numbers: the words exactly, the numbers as numbers below
    same_spec(a, b, path);
  elseif ischar(a)
    assert(ischar(b) && strcmp(a, b), [path, ': text']);
  elseif isempty(b)
    assert(isempty(a) || (isscalar(a) && isnan(a)), [path, ': null or empty']);
  else
    x = double(a(:)); y = double(b(:));
    assert(numel(x) == numel(y) && isequal(isnan(x), isnan(y)), [path, ': numbers (count or NaN)']);
    ok = ~isnan(x);
    err = abs(x(ok) - y(ok));
    global worst_rel;
    big = abs(y(ok)) >= 1e-12; % not a round-off zero
    yy = y(ok);
    worst_rel = max([worst_rel; 0; err(big) ./ abs(yy(big))]);
    % Rounding only: see the header. A difference above this is a real one.
    assert(all(err <= 1e-11 * abs(y(ok)) + 1e-14), sprintf('%s: numbers differ by %.3g', path, max(err)));
  end
end

% SPEC texts a and b: the same words and separators, and numbers equal to rounding as in same.
function same_spec(a, b, path)
  pat = '[-+]?[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?';
  assert(ischar(b) && strcmp(regexprep(a, pat, '#'), regexprep(b, pat, '#')), [path, ': spec words']);
  same(str2double(regexp(a, pat, 'match')), str2double(regexp(b, pat, 'match')), [path, ' (numbers)']);
end
