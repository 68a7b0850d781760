-- Assertions for the Lua tests: each failure is an error naming the numbers.
local check = {}

function check.near(got, want, rel, what)
    local err = math.abs(got - want) / math.abs(want)
    if not (err <= rel) then
        error(string.format("%s: got %.10g, want %.10g (relative error %.3g > %.3g)", what, got, want, err, rel), 2)
    end
    print(string.format("ok: %s = %.8g (theory %.8g, relative error %.2g, tolerance %.2g)", what, got, want, err, rel))
end

-- f() must raise an error whose message contains `text` (plain find).
function check.fails(f, text, what)
    local ok, msg = pcall(f)
    if ok then error(what .. ": expected an error mentioning '" .. text .. "', got none", 2) end
    if not tostring(msg):find(text, 1, true) then
        error(string.format("%s: error %q does not mention '%s'", what, tostring(msg), text), 2)
    end
    print("ok: " .. what .. ": " .. tostring(msg))
end

return check
