// Test of ForceBotVrClient against the real rig server (run by tools/vr-client/test/csharp_e2e.sh):
//   mono ForceBotVrClientTest.exe ws://127.0.0.1:PORT/ws SECONDS OUT.json
// As the controller: waits for the clock alignment, measures the latency of every state for SECONDS at the
// hello's rate, checks the rate and that the platforms move, sends a terrain, a contact, heartbeats, a refused
// (out-of-limit) terrain that must come back as an error, then a stop, and checks that the state's fault turns to
// vr_stop. Writes the figures to OUT.json. Exit 0 when every check holds.
using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Threading;
using ForceBot.Vr;

static class ForceBotVrClientTest
{
    static int failures;
    static void Check(bool ok, string what) { Console.WriteLine((ok ? "ok   " : "FAIL ") + what); if (!ok) failures++; }
    static string F(double v) { return v.ToString("0.000", CultureInfo.InvariantCulture); }

    static int Main(string[] args)
    {
        var uri = new Uri(args[0]);
        var seconds = double.Parse(args[1], CultureInfo.InvariantCulture);
        var lat = new List<double>();
        double xMin = double.PositiveInfinity, xMax = double.NegativeInfinity;
        using (var c = new ForceBotVrClient())
        {
            c.ConnectAsync(uri, TimeSpan.FromSeconds(5)).Wait();
            Check(c.IsController, "the first client is the controller (role " + c.Hello.Role + ")");
            Check(c.Hello.Urdf.Contains("right_x"), "hello carries the URDF");
            c.StartHeartbeats();
            c.StateReceived += s =>
            {
                if (c.ClockAligned) lock (lat) lat.Add(s.ReceivedMs - s.MonoS * 1000.0);  // + the final offset below
                xMin = Math.Min(xMin, s.Feet.Right.XM);
                xMax = Math.Max(xMax, s.Feet.Right.XM);
            };
            var t0 = DateTime.UtcNow;
            // The loop starts once the rig has loaded the trial: wait for states, and for the clock alignment.
            while ((c.StatesReceived < 10 || !c.ClockAligned) && (DateTime.UtcNow - t0).TotalSeconds < 15) Thread.Sleep(20);
            Check(c.StatesReceived >= 10 && c.ClockAligned, "states arrive and the clock is aligned");
            int n0 = c.StatesReceived;
            var m0 = c.NowMs;
            c.SendStepHeightAsync(Foot.Right, 0.0).Wait();
            c.SendContactAsync(Foot.Left, true, 0.5).Wait();
            Thread.Sleep(TimeSpan.FromSeconds(seconds));
            var rate = (c.StatesReceived - n0) / ((c.NowMs - m0) / 1000.0);
            Check(Math.Abs(rate - c.Hello.RateHz) < 0.1 * c.Hello.RateHz, "state rate " + F(rate) + " Hz at " + c.Hello.RateHz + " Hz");
            Check(xMax - xMin > 0.1, "the right platform moves (" + F(xMax - xMin) + " m)");
            c.SendStepHeightAsync(Foot.Left, 5.0).Wait();
            Thread.Sleep(200);
            var errs = c.TakeErrors();
            Check(errs.Any(e => e.Contains("outside")), "an out-of-limit terrain is refused: " + string.Join("; ", errs));
            Check(c.TakeEvents().Count > 0, "gait events arrive");
            c.SendStopAsync("csharp test").Wait();
            var deadline = DateTime.UtcNow.AddSeconds(2);
            while ((c.Latest == null || c.Latest.Fault != "vr_stop") && DateTime.UtcNow < deadline) Thread.Sleep(10);
            Check(c.Latest != null && c.Latest.Fault == "vr_stop", "stop -> fault vr_stop (" + (c.Latest == null ? "none" : c.Latest.Fault) + ")");
            List<double> sorted;
            lock (lat) sorted = lat.Select(x => x + c.OffsetMs).OrderBy(x => x).ToList();
            Check(sorted.Count == 0 || sorted[0] > -(c.BestRttMs / 2 + 0.2),
                  "clock alignment: min latency " + F(sorted.Count > 0 ? sorted[0] : 0) + " ms, best rtt " + F(c.BestRttMs) + " ms");
            Check(sorted.Count > 50, "latencies measured: " + sorted.Count);
            double med = sorted.Count > 0 ? sorted[sorted.Count / 2] : double.NaN;
            double p99 = sorted.Count > 0 ? sorted[(int)(0.99 * (sorted.Count - 1))] : double.NaN;
            Console.WriteLine("latency loop -> C# client: median " + F(med) + " ms, p99 " + F(p99) + " ms (n " + sorted.Count + ", " + c.Hello.RateHz + " Hz)");
            File.WriteAllText(args[2], "{\"client\":\"csharp\",\"rate_hz\":" + c.Hello.RateHz.ToString(CultureInfo.InvariantCulture) +
                ",\"state_rate_hz\":" + F(rate) + ",\"latency_ms\":{\"median\":" + F(med) + ",\"p99\":" + F(p99) + ",\"n\":" + sorted.Count + "},\"best_rtt_ms\":" + F(c.BestRttMs) + "}\n");
        }
        return failures == 0 ? 0 : 1;
    }
}
