// Thin Unity adapter around ForceBotVrClient (not compiled here: this machine has no UnityEngine; see README.md).
// Attach to an empty GameObject; assign the two foot transforms and the avatar root. Each frame it places the feet
// at the platform positions (rig x forward -> Unity +z, rig z up -> Unity +y), moves the avatar by the travel,
// sends heartbeats, and raycasts the scene under each swinging foot to send the height of its next landing and the
// foot's contact, as the paper's Unity side does. The rig never takes motion commands from here.
using System;
using UnityEngine;
using ForceBot.Vr;

public class ForceBotVrBehaviour : MonoBehaviour
{
    public string url = "ws://127.0.0.1:8765/ws";
    public Transform avatarRoot, rightFoot, leftFoot;
    public LayerMask terrainLayers = ~0;
    public float groundY = 0f;      // the Unity height of the flat virtual ground
    ForceBotVrClient client;
    readonly float[] sentHeight = { float.NaN, float.NaN };
    readonly bool[] sentContact = { false, false };

    async void Start()
    {
        client = new ForceBotVrClient();
        await client.ConnectAsync(new Uri(url), TimeSpan.FromSeconds(5));
        Debug.Log("ForceBot: connected as " + client.Hello.Role + " at " + client.Hello.RateHz + " Hz");
    }

    void Update()
    {
        if (client == null || client.Hello == null) return;
        client.Tick();
        var s = client.Latest;
        if (s == null) return;
        avatarRoot.position = new Vector3(0, (float)s.TravelZM, (float)s.TravelXM);
        Place(rightFoot, s.Feet.Right, Foot.Right, s);
        Place(leftFoot, s.Feet.Left, Foot.Left, s);
        if (!string.IsNullOrEmpty(s.Fault)) Debug.LogWarning("ForceBot fault: " + s.Fault);
    }

    void Place(Transform t, FootState f, Foot foot, State s)
    {
        var ground = (float)client.Hello.Rig.Workspace.GroundZM;
        t.localPosition = new Vector3(0, (float)f.ZM - ground, (float)f.XM);
        if (!client.IsController) return;
        RaycastHit hit;
        var origin = t.position + Vector3.up * 1.0f;
        float h = Physics.Raycast(origin, Vector3.down, out hit, 3f, terrainLayers) ? hit.point.y - groundY : 0f;
        h = Mathf.Round(h * 1000f) / 1000f;
        int i = (int)foot;
        if (!f.Stance && h != sentHeight[i]) { client.SendStepHeightAsync(foot, h); sentHeight[i] = h; }
        bool contact = t.position.y - groundY - h < 0.01f;
        if (contact != sentContact[i]) { client.SendContactAsync(foot, contact, Time.timeAsDouble); sentContact[i] = contact; }
    }

    void OnDestroy() { if (client != null) client.Dispose(); }
}
