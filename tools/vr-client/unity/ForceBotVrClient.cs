// ForceBot VR link client (forcebot-vr/1) for a VR engine: plain C#, no UnityEngine dependency, so it compiles and
// is tested with Mono here (tools/vr-client/test/csharp_e2e.sh) and drops into a Unity project unchanged
// (ForceBotVrBehaviour.cs is the thin MonoBehaviour around it).
// It connects (System.Net.WebSockets.ClientWebSocket), parses hello and state, exposes the foot poses, travel,
// walking speed, fault and gait events, and sends terrain / contact / heartbeat / stop / ping. It never commands
// motion. Heartbeats: call Tick() from the engine's frame loop (it sends one every 100 ms, 10 Hz), or
// StartHeartbeats() for a background timer.
// Clock: pings align this process's Stopwatch to the rig's CLOCK_MONOTONIC (the offset of the least-delayed
// exchange); LatencyMs(state) is then the time from the rig loop's publish to this client's receipt.
// Units: m, m/s, N, s. Rig frame: x forward, z up (Unity: x forward -> z, z up -> y; see the adapter).
using System;
using System.Collections.Concurrent;
using System.Collections.Generic;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using System.Net.WebSockets;
using System.Runtime.Serialization;
using System.Runtime.Serialization.Json;
using System.Text;
using System.Threading;
using System.Threading.Tasks;

namespace ForceBot.Vr
{
    [DataContract] public sealed class Workspace
    {
        [DataMember(Name = "x_range_m")] public double XRangeM;
        [DataMember(Name = "z_range_m")] public double ZRangeM;
        [DataMember(Name = "x_center_m")] public double XCenterM;
        [DataMember(Name = "ground_z_m")] public double GroundZM;
    }
    [DataContract] public sealed class Travel
    {
        [DataMember(Name = "x_min_m")] public double XMinM;
        [DataMember(Name = "x_max_m")] public double XMaxM;
        [DataMember(Name = "z_min_m")] public double ZMinM;
        [DataMember(Name = "z_max_m")] public double ZMaxM;
    }
    [DataContract] public sealed class Plate
    {
        [DataMember(Name = "length_m")] public double LengthM;
        [DataMember(Name = "width_m")] public double WidthM;
        [DataMember(Name = "thickness_m")] public double ThicknessM;
    }
    [DataContract] public sealed class RigDescription
    {
        [DataMember(Name = "name")] public string Name;
        [DataMember(Name = "workspace")] public Workspace Workspace;
        [DataMember(Name = "travel")] public Travel Travel;
        [DataMember(Name = "plate")] public Plate Plate;
        [DataMember(Name = "foot_spacing_m")] public double FootSpacingM;
    }
    [DataContract] public sealed class Hello
    {
        [DataMember(Name = "protocol")] public string Protocol;
        [DataMember(Name = "rate_hz")] public double RateHz;
        [DataMember(Name = "role")] public string Role;
        [DataMember(Name = "rig")] public RigDescription Rig;
        [DataMember(Name = "urdf")] public string Urdf;
    }
    [DataContract] public sealed class FootState
    {
        [DataMember(Name = "x_m")] public double XM;
        [DataMember(Name = "z_m")] public double ZM;
        [DataMember(Name = "vx_mps")] public double VxMps;
        [DataMember(Name = "vz_mps")] public double VzMps;
        [DataMember(Name = "fx_N")] public double? FxN;
        [DataMember(Name = "fz_N")] public double? FzN;
        [DataMember(Name = "phase")] public string Phase;
        public bool Stance { get { return Phase == "stance"; } }
    }
    [DataContract] public sealed class Feet
    {
        [DataMember(Name = "right")] public FootState Right;
        [DataMember(Name = "left")] public FootState Left;
    }
    [DataContract] public sealed class GaitEvent
    {
        [DataMember(Name = "foot")] public string Foot;
        [DataMember(Name = "kind")] public string Kind;
        [DataMember(Name = "t_s")] public double TS;
    }
    [DataContract] public sealed class State
    {
        [DataMember(Name = "seq")] public long Seq;
        [DataMember(Name = "t_s")] public double TS;
        [DataMember(Name = "mono_s")] public double MonoS;
        [DataMember(Name = "feet")] public Feet Feet;
        [DataMember(Name = "walk_speed_mps")] public double WalkSpeedMps;
        [DataMember(Name = "travel_x_m")] public double TravelXM;
        [DataMember(Name = "travel_z_m")] public double TravelZM;
        [DataMember(Name = "mode")] public string Mode;
        [DataMember(Name = "fault")] public string Fault;
        [DataMember(Name = "events")] public GaitEvent[] Events;
        public double ReceivedMs;  // this client's Stopwatch at receipt
    }
    [DataContract] sealed class Envelope
    {
        [DataMember(Name = "type")] public string Type;
        [DataMember(Name = "message")] public string Message;
        [DataMember(Name = "client_t_ms")] public double ClientTMs;
        [DataMember(Name = "server_mono_s")] public double ServerMonoS;
    }

    public enum Foot { Right, Left }

    public sealed class ForceBotVrClient : IDisposable
    {
        readonly ClientWebSocket ws = new ClientWebSocket();
        readonly Stopwatch clock = Stopwatch.StartNew();
        readonly SemaphoreSlim sendLock = new SemaphoreSlim(1, 1);
        readonly CancellationTokenSource cts = new CancellationTokenSource();
        readonly ConcurrentQueue<GaitEvent> events = new ConcurrentQueue<GaitEvent>();
        readonly ConcurrentQueue<string> errors = new ConcurrentQueue<string>();
        double bestRttMs = double.PositiveInfinity, offsetMs = double.NaN, lastHeartbeatMs = -1e9;
        int pings;
        Timer heartbeatTimer;
        Task receiveTask, pingTask;
        public bool Running { get { return receiveTask != null && !receiveTask.IsCompleted && pingTask != null; } }
        volatile State latest;

        public Hello Hello { get; private set; }
        public bool IsController { get { return Hello != null && Hello.Role == "controller"; } }
        public State Latest { get { return latest; } }
        public int StatesReceived { get; private set; }
        public int PongsReceived { get; private set; }
        public bool ClockAligned { get { return PongsReceived >= 5; } }
        public event Action<State> StateReceived;  // on the receive thread

        public double NowMs { get { return clock.Elapsed.TotalMilliseconds; } }

        // Connects to ws://HOST:PORT/ws (append ?token=T for a non-loopback rig) and waits for hello.
        public async Task ConnectAsync(Uri uri, TimeSpan timeout)
        {
            using (var t = new CancellationTokenSource(timeout))
                await ws.ConnectAsync(uri, t.Token);
            var first = await ReceiveTextAsync(cts.Token);
            var env = Parse<Envelope>(first);
            if (env.Type != "hello") throw new InvalidDataException("forcebot-vr: expected hello, got " + env.Type);
            Hello = Parse<Hello>(first);
            if (Hello.Protocol != "forcebot-vr/1") throw new InvalidDataException("forcebot-vr: protocol " + Hello.Protocol);
            receiveTask = Task.Run(ReceiveLoop);
            pingTask = Task.Run(PingLoop);
        }

        // Gait events since the last call.
        public List<GaitEvent> TakeEvents()
        {
            var l = new List<GaitEvent>();
            GaitEvent e;
            while (events.TryDequeue(out e)) l.Add(e);
            return l;
        }
        public List<string> TakeErrors()
        {
            var l = new List<string>();
            string e;
            while (errors.TryDequeue(out e)) l.Add(e);
            return l;
        }

        // Latency of a state from the rig loop's publish to its receipt here [ms], with the best clock offset known
        // now (NaN before the clock is aligned). For a figure over a run, keep ReceivedMs - MonoS * 1000 per state
        // and add OffsetMs at the end: an early offset comes from a slower ping.
        public double LatencyMs(State s)
        {
            return ClockAligned ? s.ReceivedMs + offsetMs - s.MonoS * 1000.0 : double.NaN;
        }
        // This client's Stopwatch + OffsetMs = the rig's CLOCK_MONOTONIC [ms]; BestRttMs bounds its error (half of it).
        public double OffsetMs { get { return offsetMs; } }
        public double BestRttMs { get { return bestRttMs; } }

        static string FootName(Foot f) { return f == Foot.Right ? "right" : "left"; }
        static string Num(double v) { return v.ToString("R", CultureInfo.InvariantCulture); }

        public Task SendStepHeightAsync(Foot foot, double stepHeightM)
        {
            return SendAsync("{\"type\":\"terrain\",\"foot\":\"" + FootName(foot) + "\",\"step_height_m\":" + Num(stepHeightM) + "}");
        }
        public Task SendSlopeAsync(double slopeDeg) { return SendAsync("{\"type\":\"terrain\",\"slope_deg\":" + Num(slopeDeg) + "}"); }
        public Task SendContactAsync(Foot foot, bool contact, double vrTimeS)
        {
            return SendAsync("{\"type\":\"contact\",\"foot\":\"" + FootName(foot) + "\",\"contact\":" + (contact ? "true" : "false") +
                             ",\"t_s\":" + Num(vrTimeS) + "}");
        }
        public Task SendHeartbeatAsync() { lastHeartbeatMs = NowMs; return SendAsync("{\"type\":\"heartbeat\"}"); }
        public Task SendStopAsync(string reason)
        {
            var r = (reason ?? "").Replace("\\", "\\\\").Replace("\"", "\\\"");
            return SendAsync("{\"type\":\"stop\",\"reason\":\"" + r + "\"}");
        }

        // From the engine's frame loop: a heartbeat every 100 ms.
        public void Tick() { if (NowMs - lastHeartbeatMs >= 100) SendHeartbeatAsync(); }
        public void StartHeartbeats() { heartbeatTimer = new Timer(_ => SendHeartbeatAsync(), null, 0, 100); }

        async Task SendAsync(string text)
        {
            if (ws.State != WebSocketState.Open) return;
            var bytes = Encoding.UTF8.GetBytes(text);
            await sendLock.WaitAsync();
            try { await ws.SendAsync(new ArraySegment<byte>(bytes), WebSocketMessageType.Text, true, cts.Token); }
            catch (Exception) { }
            finally { sendLock.Release(); }
        }

        async Task PingLoop()
        {
            while (!cts.IsCancellationRequested && ws.State == WebSocketState.Open)
            {
                await SendAsync("{\"type\":\"ping\",\"id\":" + (++pings) + ",\"client_t_ms\":" + Num(NowMs) + "}");
                try { await Task.Delay(200, cts.Token); } catch (TaskCanceledException) { return; }
            }
        }

        async Task ReceiveLoop()
        {
            try
            {
                while (!cts.IsCancellationRequested && ws.State == WebSocketState.Open)
                {
                    var text = await ReceiveTextAsync(cts.Token);
                    if (text == null) return;
                    var now = NowMs;
                    var env = Parse<Envelope>(text);
                    if (env.Type == "state")
                    {
                        var s = Parse<State>(text);
                        s.ReceivedMs = now;
                        latest = s;
                        StatesReceived++;
                        if (s.Events != null) foreach (var e in s.Events) events.Enqueue(e);
                        var h = StateReceived;
                        if (h != null) h(s);
                    }
                    else if (env.Type == "pong")
                    {
                        var rtt = now - env.ClientTMs;
                        if (rtt < bestRttMs) { bestRttMs = rtt; offsetMs = env.ServerMonoS * 1000.0 - (env.ClientTMs + rtt / 2); }
                        PongsReceived++;
                    }
                    else if (env.Type == "error") errors.Enqueue(env.Message);
                }
            }
            catch (Exception) { }
        }

        async Task<string> ReceiveTextAsync(CancellationToken token)
        {
            var buf = new byte[64 * 1024];
            using (var ms = new MemoryStream())
            {
                while (true)
                {
                    var r = await ws.ReceiveAsync(new ArraySegment<byte>(buf), token);
                    if (r.MessageType == WebSocketMessageType.Close) return null;
                    ms.Write(buf, 0, r.Count);
                    if (r.EndOfMessage) return Encoding.UTF8.GetString(ms.ToArray());
                }
            }
        }

        static readonly ConcurrentDictionary<Type, DataContractJsonSerializer> serializers =
            new ConcurrentDictionary<Type, DataContractJsonSerializer>();
        static T Parse<T>(string text)
        {
            var ser = serializers.GetOrAdd(typeof(T), t => new DataContractJsonSerializer(t));
            using (var ms = new MemoryStream(Encoding.UTF8.GetBytes(text))) return (T)ser.ReadObject(ms);
        }

        public void Dispose()
        {
            if (heartbeatTimer != null) heartbeatTimer.Dispose();
            cts.Cancel();
            try { ws.CloseAsync(WebSocketCloseStatus.NormalClosure, "bye", CancellationToken.None).Wait(1000); } catch (Exception) { }
            ws.Dispose();
        }
    }
}
